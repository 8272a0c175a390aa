//! Convex primitives a tool is assembled from, in millimetres in the tool's own frame:
//! x along the tool's length, y across it, z up from the flat back (z = 0) the tool rests on.
//!
//! Every primitive lies "flat": boxes and ellipsoids turn only about z, capsules run parallel
//! to the xy plane, cylinders stand on their axis along z. That keeps bounding boxes, masses
//! and the MJCF text exact and simple. Imported tools add `Hull`: a convex piece of a user's
//! mesh, its own MuJoCo mesh asset.
use std::fmt::Write;

/// One convex primitive (all lengths in mm).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Box centred at `c`, half sizes `half`, turned `yaw` radians about z.
    Box { c: [f64; 3], half: [f64; 3], yaw: f64 },
    /// Capsule between two points at the same height, radius `r`.
    Capsule { a: [f64; 3], b: [f64; 3], r: f64 },
    /// Cylinder with a vertical axis, centre `c`, radius `r`, half height `hh`.
    Cylinder { c: [f64; 3], r: f64, hh: f64 },
    /// Ellipsoid centred at `c`, semi-axes `radii`, turned `yaw` about z.
    Ellipsoid { c: [f64; 3], radii: [f64; 3], yaw: f64 },
    /// A convex hull of an imported mesh, a MuJoCo mesh asset of its own.
    Hull(std::sync::Arc<Hull>),
}

/// One convex piece of an imported tool: the mesh asset `name` (tool frame, mm).
#[derive(Debug, Clone, PartialEq)]
pub struct Hull {
    pub name: String,
    pub mesh: super::mesh::TriMesh,
}

impl Hull {
    /// The `<mesh>` asset, vertices in metres.
    pub fn asset_xml(&self) -> String {
        let v: Vec<String> = self.mesh.verts.iter().map(|p| v3(*p)).collect();
        let f: Vec<String> = self.mesh.tris.iter().map(|t| format!("{} {} {}", t[0], t[1], t[2])).collect();
        format!(r#"<mesh name="{}" vertex="{}" face="{}"/>"#, self.name, v.join("  "), f.join("  "))
    }
}

/// A named part of a tool (several primitives may share a role such as "ring" or "blade").
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    pub role: &'static str,
    pub shape: Shape,
}

impl Shape {
    /// Axis-aligned bounds in the tool frame: (min, max), mm.
    pub fn aabb(&self) -> ([f64; 3], [f64; 3]) {
        match *self {
            Shape::Box { c, half, yaw } => {
                let (s, co) = (yaw.sin().abs(), yaw.cos().abs());
                let ex = half[0] * co + half[1] * s;
                let ey = half[0] * s + half[1] * co;
                ([c[0] - ex, c[1] - ey, c[2] - half[2]], [c[0] + ex, c[1] + ey, c[2] + half[2]])
            }
            Shape::Capsule { a, b, r } => (
                [a[0].min(b[0]) - r, a[1].min(b[1]) - r, a[2].min(b[2]) - r],
                [a[0].max(b[0]) + r, a[1].max(b[1]) + r, a[2].max(b[2]) + r],
            ),
            Shape::Cylinder { c, r, hh } => ([c[0] - r, c[1] - r, c[2] - hh], [c[0] + r, c[1] + r, c[2] + hh]),
            Shape::Ellipsoid { c, radii, yaw } => {
                let (s, co) = (yaw.sin(), yaw.cos());
                let ex = ((radii[0] * co).powi(2) + (radii[1] * s).powi(2)).sqrt();
                let ey = ((radii[0] * s).powi(2) + (radii[1] * co).powi(2)).sqrt();
                ([c[0] - ex, c[1] - ey, c[2] - radii[2]], [c[0] + ex, c[1] + ey, c[2] + radii[2]])
            }
            Shape::Hull(ref h) => h.mesh.aabb(),
        }
    }

    /// Volume in mm^3, computed the way MuJoCo computes geom volume for its mass.
    pub fn volume(&self) -> f64 {
        use std::f64::consts::PI;
        match *self {
            Shape::Box { half, .. } => 8.0 * half[0] * half[1] * half[2],
            Shape::Capsule { a, b, r } => {
                let len = dist2(a, b);
                PI * r * r * len + 4.0 / 3.0 * PI * r * r * r
            }
            Shape::Cylinder { r, hh, .. } => PI * r * r * 2.0 * hh,
            Shape::Ellipsoid { radii, .. } => 4.0 / 3.0 * PI * radii[0] * radii[1] * radii[2],
            Shape::Hull(ref h) => super::mesh::mass::mass_props(&h.mesh).volume,
        }
    }

    /// The smallest dimension of the primitive (its "thickness"), mm.
    pub fn min_dim(&self) -> f64 {
        match *self {
            Shape::Box { half, .. } => 2.0 * half[0].min(half[1]).min(half[2]),
            Shape::Capsule { r, .. } => 2.0 * r,
            Shape::Cylinder { r, hh, .. } => 2.0 * r.min(hh),
            Shape::Ellipsoid { radii, .. } => 2.0 * radii[0].min(radii[1]).min(radii[2]),
            Shape::Hull(ref h) => {
                let (lo, hi) = h.mesh.aabb();
                (0..3).map(|k| hi[k] - lo[k]).fold(f64::MAX, f64::min)
            }
        }
    }

    pub fn translate(&mut self, d: [f64; 2]) {
        let mv = |p: &mut [f64; 3]| {
            p[0] += d[0];
            p[1] += d[1];
        };
        match self {
            Shape::Box { c, .. } | Shape::Cylinder { c, .. } | Shape::Ellipsoid { c, .. } => mv(c),
            Shape::Capsule { a, b, .. } => {
                mv(a);
                mv(b);
            }
            Shape::Hull(h) => std::sync::Arc::make_mut(h).mesh.map_verts(|mut p| {
                mv(&mut p);
                p
            }),
        }
    }

    /// MJCF `type=... size=... pos/fromto/quat` attributes, in metres.
    pub fn mjcf_attrs(&self) -> String {
        let mut s = String::new();
        match *self {
            Shape::Box { c, half, yaw } => {
                write!(s, r#"type="box" size="{}" pos="{}""#, v3(half), v3(c)).unwrap();
                if yaw != 0.0 {
                    write!(s, r#" quat="{}""#, yaw_quat(yaw)).unwrap();
                }
            }
            Shape::Capsule { a, b, r } => {
                write!(s, r#"type="capsule" size="{}" fromto="{} {}""#, num(r), v3(a), v3(b)).unwrap();
            }
            Shape::Cylinder { c, r, hh } => {
                write!(s, r#"type="cylinder" size="{} {}" pos="{}""#, num(r), num(hh), v3(c)).unwrap();
            }
            Shape::Ellipsoid { c, radii, yaw } => {
                write!(s, r#"type="ellipsoid" size="{}" pos="{}""#, v3(radii), v3(c)).unwrap();
                if yaw != 0.0 {
                    write!(s, r#" quat="{}""#, yaw_quat(yaw)).unwrap();
                }
            }
            Shape::Hull(ref h) => write!(s, r#"type="mesh" mesh="{}""#, h.name).unwrap(),
        }
        s
    }
}

fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// A length in mm written in metres with 6 decimals (1 um), trailing zeros trimmed.
pub fn num(mm: f64) -> String {
    fmt_fixed(mm / 1000.0, 6)
}

/// `x` with `dec` decimals, trailing zeros trimmed, no "-0".
pub fn fmt_fixed(x: f64, dec: usize) -> String {
    let mut s = format!("{:.*}", dec, x);
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".into();
    }
    s
}

fn v3(p: [f64; 3]) -> String {
    format!("{} {} {}", num(p[0]), num(p[1]), num(p[2]))
}

fn yaw_quat(yaw: f64) -> String {
    format!("{} 0 0 {}", fmt_fixed((0.5 * yaw).cos(), 8), fmt_fixed((0.5 * yaw).sin(), 8))
}

/// Round to 0.01 mm so generated parameters are short decimals.
pub fn r2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

/// Assembles parts; every helper puts the part's underside on z = 0 unless it says otherwise.
#[derive(Debug, Default, Clone)]
pub struct Builder {
    pub parts: Vec<Part>,
}

impl Builder {
    pub fn push(&mut self, role: &'static str, shape: Shape) {
        self.parts.push(Part { role, shape });
    }

    /// A flat bar (box) whose centre line runs from `a` to `b`, width `w`, thickness `t`,
    /// underside at `z0`; `ext` lengthens it at both ends (to close joints of polylines).
    #[allow(clippy::too_many_arguments)]
    pub fn bar_z(&mut self, role: &'static str, a: [f64; 2], b: [f64; 2], w: f64, z0: f64, t: f64, ext: f64) {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = (dx * dx + dy * dy).sqrt();
        let yaw = dy.atan2(dx);
        let c = [r2(0.5 * (a[0] + b[0])), r2(0.5 * (a[1] + b[1])), r2(z0 + 0.5 * t)];
        let half = [r2(0.5 * len + ext), r2(0.5 * w), r2(0.5 * t)];
        let yaw = (yaw * 1e6).round() / 1e6;
        self.push(role, Shape::Box { c, half, yaw });
    }

    pub fn bar(&mut self, role: &'static str, a: [f64; 2], b: [f64; 2], w: f64, t: f64) {
        self.bar_z(role, a, b, w, 0.0, t, 0.0);
    }

    /// An axis-aligned plate centred at (x, y).
    pub fn plate(&mut self, role: &'static str, c: [f64; 2], len: f64, w: f64, t: f64) {
        self.bar(role, [c[0] - 0.5 * len, c[1]], [c[0] + 0.5 * len, c[1]], w, t);
    }

    /// Bars along a polyline with width going linearly from `w0` to `w1`; inner joints are
    /// closed by lengthening each bar by half its width.
    pub fn poly(&mut self, role: &'static str, pts: &[[f64; 2]], w0: f64, w1: f64, t: f64) {
        let n = pts.len() - 1;
        for i in 0..n {
            let f = (i as f64 + 0.5) / n as f64;
            let w = w0 + (w1 - w0) * f;
            let ext = if n > 1 { 0.5 * w.min(3.0) } else { 0.0 };
            self.bar_z(role, pts[i], pts[i + 1], w, 0.0, t, ext);
        }
    }

    /// A straight bar tapering from `w0` to `w1` in `n` steps.
    #[allow(clippy::too_many_arguments)]
    pub fn taper(&mut self, role: &'static str, a: [f64; 2], b: [f64; 2], w0: f64, w1: f64, t: f64, n: usize) {
        let pts: Vec<[f64; 2]> =
            (0..=n).map(|i| lerp2(a, b, i as f64 / n as f64)).collect();
        for i in 0..n {
            let f = (i as f64 + 0.5) / n as f64;
            self.bar_z(role, pts[i], pts[i + 1], w0 + (w1 - w0) * f, 0.0, t, 0.0);
        }
    }

    /// A round rod (capsule) of radius `r` resting on z = 0.
    pub fn rod(&mut self, role: &'static str, a: [f64; 2], b: [f64; 2], r: f64) {
        let z = r2(r);
        self.push(role, Shape::Capsule { a: [r2(a[0]), r2(a[1]), z], b: [r2(b[0]), r2(b[1]), z], r: r2(r) });
    }

    /// A closed ring of `n` capsules along an ellipse (centre-line semi-axes `rx`, `ry`,
    /// turned `rot`), wire radius `rw`: a non-convex handle from convex pieces.
    #[allow(clippy::too_many_arguments)]
    pub fn ring(&mut self, role: &'static str, c: [f64; 2], rx: f64, ry: f64, rot: f64, rw: f64, n: usize) {
        let pts: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * (i as f64 + 0.5) / n as f64;
                let (x, y) = (rx * a.cos(), ry * a.sin());
                [c[0] + x * rot.cos() - y * rot.sin(), c[1] + x * rot.sin() + y * rot.cos()]
            })
            .collect();
        for i in 0..n {
            self.rod(role, pts[i], pts[(i + 1) % n], rw);
        }
    }

    /// A vertical cylinder (pivot screw, stud) with its underside at `z0`.
    pub fn stud(&mut self, role: &'static str, c: [f64; 2], r: f64, z0: f64, h: f64) {
        self.push(role, Shape::Cylinder { c: [r2(c[0]), r2(c[1]), r2(z0 + 0.5 * h)], r: r2(r), hh: r2(0.5 * h) });
    }

    /// A flat ellipsoid (bulb, rounded tip) resting on z = 0.
    pub fn bulb(&mut self, role: &'static str, c: [f64; 2], rx: f64, ry: f64, rz: f64, yaw: f64) {
        let yaw = (yaw * 1e6).round() / 1e6;
        self.push(role, Shape::Ellipsoid { c: [r2(c[0]), r2(c[1]), r2(rz)], radii: [r2(rx), r2(ry), r2(rz)], yaw });
    }

    /// Centre of mass of all parts (uniform density), x and y, mm.
    pub fn com_xy(&self) -> [f64; 2] {
        let mut m = 0.0;
        let mut c = [0.0; 2];
        for p in &self.parts {
            let v = p.shape.volume();
            let (a, b) = p.shape.aabb();
            m += v;
            c[0] += v * 0.5 * (a[0] + b[0]);
            c[1] += v * 0.5 * (a[1] + b[1]);
        }
        [c[0] / m, c[1] / m]
    }

    /// Bounds of all parts: (min, max), mm.
    pub fn aabb(&self) -> ([f64; 3], [f64; 3]) {
        let mut lo = [f64::MAX; 3];
        let mut hi = [f64::MIN; 3];
        for p in &self.parts {
            let (a, b) = p.shape.aabb();
            for k in 0..3 {
                lo[k] = lo[k].min(a[k]);
                hi[k] = hi[k].max(b[k]);
            }
        }
        (lo, hi)
    }
}

pub fn lerp2(a: [f64; 2], b: [f64; 2], f: f64) -> [f64; 2] {
    [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f]
}

/// Points along a circular arc of radius `rad` starting at `start` heading `h0` (radians),
/// turning by `turn` (positive: to +y), `n` segments. Returns n + 1 points.
pub fn arc(start: [f64; 2], h0: f64, rad: f64, turn: f64, n: usize) -> Vec<[f64; 2]> {
    let mut pts = vec![start];
    let step = turn / n as f64;
    let chord = 2.0 * rad * (0.5 * step.abs()).sin();
    let mut h = h0;
    let mut p = start;
    for _ in 0..n {
        let mid = h + 0.5 * step;
        p = [p[0] + chord * mid.cos(), p[1] + chord * mid.sin()];
        pts.push(p);
        h += step;
    }
    pts
}
