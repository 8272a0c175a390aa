use std::fmt;

/// Kinds of named MuJoCo objects that can be looked up by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObjKind {
    Body,
    Joint,
    Geom,
    Site,
    Camera,
    Actuator,
    Texture,
    /// A `<custom><numeric>` entry: named model data.
    Numeric,
}

impl ObjKind {
    pub(crate) fn mjobj(self) -> i32 {
        use super::sys::*;
        (match self {
            ObjKind::Body => mjOBJ_BODY,
            ObjKind::Joint => mjOBJ_JOINT,
            ObjKind::Geom => mjOBJ_GEOM,
            ObjKind::Site => mjOBJ_SITE,
            ObjKind::Camera => mjOBJ_CAMERA,
            ObjKind::Actuator => mjOBJ_ACTUATOR,
            ObjKind::Texture => mjOBJ_TEXTURE,
            ObjKind::Numeric => mjOBJ_NUMERIC,
        }) as i32
    }
}

impl fmt::Display for ObjKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ObjKind::Body => "body",
            ObjKind::Joint => "joint",
            ObjKind::Geom => "geom",
            ObjKind::Site => "site",
            ObjKind::Camera => "camera",
            ObjKind::Actuator => "actuator",
            ObjKind::Texture => "texture",
            ObjKind::Numeric => "numeric",
        })
    }
}

/// Everything that can go wrong talking to MuJoCo or the offscreen GL context.
#[derive(Debug, thiserror::Error)]
pub enum MjError {
    #[error("{file}: {message}")]
    Load { file: String, message: String },
    #[error("model has no {kind} named '{name}'")]
    MissingName { kind: ObjKind, name: String },
    #[error("MuJoCo error: {0}")]
    Fatal(String),
    #[error("unstable simulation at t={time:.4}s (bad {what}); the state was reset")]
    Unstable { time: f64, what: &'static str },
    #[error("contact buffer full at t={time:.4}s ({limit} contacts); raise nconmax/njmax in <size>")]
    ContactBufferFull { time: f64, limit: i32 },
    #[error("constraint buffer full at t={time:.4}s; raise njmax in <size>")]
    ConstraintBufferFull { time: f64 },
    #[error("render: {0}")]
    Render(String),
    #[error("invalid argument: {0}")]
    Invalid(String),
}
