//! Procedural designs of the instrument types. Each design draws its proportions from a
//! seeded RNG; `style` picks the shape family (seen tools use the common family of a type,
//! unseen tools a different one, e.g. straight vs bayonet forceps).
//!
//! All lengths are millimetres in the tool frame (x from the back end towards the tip,
//! y across, z up from the flat underside at z = 0).
use std::f64::consts::FRAC_PI_2;

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::prim::{arc, lerp2, r2, Builder};

/// The instrument types of the library.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ToolKind {
    Scalpel,
    ThumbForceps,
    TissueForceps,
    MayoScissors,
    MetzenbaumScissors,
    Hemostat,
    NeedleHolder,
    Retractor,
    Probe,
    /// An imported instrument of none of the types above.
    Other,
    /// An object of the graded set (`graded.rs`), not an instrument.
    Graded,
}

impl ToolKind {
    pub const ALL: [ToolKind; 9] = [
        ToolKind::Scalpel,
        ToolKind::ThumbForceps,
        ToolKind::TissueForceps,
        ToolKind::MayoScissors,
        ToolKind::MetzenbaumScissors,
        ToolKind::Hemostat,
        ToolKind::NeedleHolder,
        ToolKind::Retractor,
        ToolKind::Probe,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            ToolKind::Scalpel => "scalpel",
            ToolKind::ThumbForceps => "thumb_forceps",
            ToolKind::TissueForceps => "tissue_forceps",
            ToolKind::MayoScissors => "mayo_scissors",
            ToolKind::MetzenbaumScissors => "metzenbaum_scissors",
            ToolKind::Hemostat => "hemostat",
            ToolKind::NeedleHolder => "needle_holder",
            ToolKind::Retractor => "retractor",
            ToolKind::Probe => "probe",
            ToolKind::Other => "other",
            ToolKind::Graded => "graded",
        }
    }

    /// The kind named `s` (as written by `as_str`).
    pub fn parse(s: &str) -> Option<ToolKind> {
        ToolKind::ALL.into_iter().chain([ToolKind::Other, ToolKind::Graded]).find(|k| k.as_str() == s)
    }

    /// The shape family used for the seen tools and the one held out for unseen tools.
    pub fn styles(self) -> (&'static str, &'static str) {
        match self {
            ToolKind::Scalpel => ("no3 handle, no10 belly blade", "no7 slim handle, no11 pointed blade"),
            ToolKind::ThumbForceps => ("straight, serrated", "bayonet"),
            ToolKind::TissueForceps => ("straight taper, 1x2 teeth", "Adson: wide grip, stepped fine tip"),
            ToolKind::MayoScissors => ("straight blades, equal rings", "curved blades, unequal rings"),
            ToolKind::MetzenbaumScissors => ("gently curved blades, round rings", "angled blades, oval rings"),
            ToolKind::Hemostat => ("Kelly, straight or curved jaws", "Mixter right-angle jaws"),
            ToolKind::NeedleHolder => ("Mayo-Hegar, ring handles", "Castroviejo spring handle"),
            ToolKind::Retractor => ("Senn: rake and blade", "Army-Navy: two blades, window handle"),
            ToolKind::Probe => ("straight, eye and handle", "S-bent, double bulb"),
            ToolKind::Other => ("imported", "imported"),
            ToolKind::Graded => ("graded object", "graded object"),
        }
    }
}

impl std::fmt::Display for ToolKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A design: the parts plus where a parallel gripper should pinch it (tool frame, mm).
pub struct Design {
    pub b: Builder,
    /// Grasp centre (x, y), the part pinched, and the closing direction (radians about z).
    pub grasp: ([f64; 2], &'static str, f64),
}

fn u(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    r2(rng.gen_range(lo..hi))
}

pub fn design(kind: ToolKind, unseen: bool, rng: &mut ChaCha8Rng, variant: usize) -> Design {
    match kind {
        ToolKind::Scalpel => scalpel(rng, unseen),
        ToolKind::ThumbForceps => thumb_forceps(rng, unseen),
        ToolKind::TissueForceps => tissue_forceps(rng, unseen),
        ToolKind::MayoScissors => scissors(rng, false, unseen),
        ToolKind::MetzenbaumScissors => scissors(rng, true, unseen),
        ToolKind::Hemostat => hemostat(rng, unseen, variant),
        ToolKind::NeedleHolder => needle_holder(rng, unseen),
        ToolKind::Retractor => retractor(rng, unseen),
        ToolKind::Probe => probe(rng, unseen),
        ToolKind::Other | ToolKind::Graded => unreachable!("the catalogue designs only ToolKind::ALL"),
    }
}

fn scalpel(rng: &mut ChaCha8Rng, unseen: bool) -> Design {
    let mut b = Builder::default();
    if !unseen {
        // No. 3 handle: flat, ribbed grip, with a No. 10 blade (curved belly).
        let lh = u(rng, 118.0, 128.0);
        let w = u(rng, 8.5, 10.0);
        let t = u(rng, 2.4, 2.9);
        b.bar("handle", [0.0, 0.0], [8.0, 0.0], 0.75 * w, t);
        b.bar("handle", [8.0, 0.0], [lh, 0.0], w, t);
        for k in 0..5 {
            let x = 0.22 * lh + 3.5 * k as f64;
            b.bar_z("grip", [x, -0.5 * w + 1.0], [x, 0.5 * w - 1.0], 1.6, t - 1.0, 1.5, 0.0);
        }
        b.bar("blade_mount", [lh - 2.0, 0.0], [lh + 14.0, 0.0], 4.0, 2.0);
        let bl = u(rng, 26.0, 34.0);
        let bw = u(rng, 6.5, 8.0);
        let x0 = lh + 4.0;
        b.bar("blade", [x0, 0.0], [x0 + bl, 0.0], bw, 1.6);
        b.bulb("blade", [x0 + 0.72 * bl, -0.2 * bw], 0.3 * bl, 0.62 * bw, 0.8, 0.0);
        b.bar("blade", [x0 + bl - 1.0, 0.0], [x0 + bl + 6.0, 0.3 * bw], 3.0, 1.6);
        Design { b, grasp: ([0.55 * lh, 0.0], "handle", FRAC_PI_2) }
    } else {
        // No. 7 handle: long and slim, round at the back, with a No. 11 pointed blade.
        let lh = u(rng, 150.0, 160.0);
        let r = u(rng, 2.4, 2.8);
        let t = u(rng, 2.3, 2.6);
        b.rod("handle", [3.0, 0.0], [0.68 * lh, 0.0], r);
        b.taper("handle", [0.66 * lh, 0.0], [lh, 0.0], 6.5, 4.5, t, 3);
        b.bar("blade_mount", [lh - 2.0, 0.0], [lh + 12.0, 0.0], 3.6, 2.0);
        let bl = u(rng, 30.0, 36.0);
        let bw = u(rng, 6.0, 7.5);
        let x0 = lh + 3.0;
        b.taper("blade", [x0, 0.0], [x0 + bl, 0.5 * bw - 1.5], bw, 1.6, 1.6, 4);
        Design { b, grasp: ([0.4 * lh, 0.0], "handle", FRAC_PI_2) }
    }
}

/// Two arms joined at the back (x = 0): centre lines given per arm, mirrored in y.
fn forceps_arms(b: &mut Builder, arm: &[[f64; 2]], w0: f64, w1: f64, t: f64) {
    let mirror: Vec<[f64; 2]> = arm.iter().map(|p| [p[0], -p[1]]).collect();
    b.poly("arm", arm, w0, w1, t);
    b.poly("arm", &mirror, w0, w1, t);
}

fn thumb_forceps(rng: &mut ChaCha8Rng, unseen: bool) -> Design {
    let mut b = Builder::default();
    let t = u(rng, 1.8, 2.2);
    let jl = u(rng, 12.0, 16.0);
    if !unseen {
        let l = u(rng, 125.0, 160.0);
        let wb = u(rng, 8.0, 10.0);
        let wt = u(rng, 2.0, 3.0);
        let g = u(rng, 8.0, 12.0);
        b.plate("joint", [0.5 * jl, 0.0], jl, 2.0 * wb, t + 0.4);
        let arm = [[jl - 2.0, 0.5 * wb], [0.5 * l, 0.25 * (wb + g)], [l, 0.5 * g]];
        forceps_arms(&mut b, &arm, wb, wt, t);
        for k in 0..6 {
            let x = 0.42 * l + 3.0 * k as f64;
            let f = (x - arm[0][0]) / (l - arm[0][0]);
            let yc = 0.5 * wb + (0.5 * g - 0.5 * wb) * f;
            let w = wb + (wt - wb) * f;
            for s in [1.0, -1.0] {
                b.bar_z("grip", [x, s * (yc - 0.35 * w)], [x, s * (yc + 0.35 * w)], 1.6, t - 1.0, 1.5, 0.0);
            }
        }
        Design { b, grasp: ([jl + 12.0, 0.0], "arms", FRAC_PI_2) }
    } else {
        // Bayonet: the front half is offset sideways by a dog-leg.
        let l = u(rng, 170.0, 190.0);
        let wb = u(rng, 7.0, 8.5);
        let wt = u(rng, 1.8, 2.4);
        let g = u(rng, 7.0, 10.0);
        let off = u(rng, 7.0, 10.0);
        b.plate("joint", [0.5 * jl, 0.0], jl, 2.0 * wb, t + 0.4);
        for s in [1.0, -1.0] {
            let yb = s * 0.5 * wb;
            let ym = s * 0.25 * (wb + g);
            let arm = [[jl - 2.0, yb], [0.48 * l, ym], [0.58 * l, ym + off], [l, s * 0.5 * g + off]];
            b.poly("arm", &arm, wb, wt, t);
        }
        for k in 0..5 {
            let x = 0.25 * l + 3.0 * k as f64;
            b.bar_z("grip", [x, -0.5 * wb - 0.3 * wb], [x, 0.5 * wb + 0.3 * wb], 1.6, t - 1.0, 1.5, 0.0);
        }
        Design { b, grasp: ([jl + 12.0, 0.0], "arms", FRAC_PI_2) }
    }
}

fn tissue_forceps(rng: &mut ChaCha8Rng, unseen: bool) -> Design {
    let mut b = Builder::default();
    let t = u(rng, 1.9, 2.3);
    let jl = u(rng, 12.0, 15.0);
    if !unseen {
        let l = u(rng, 130.0, 160.0);
        let wb = u(rng, 9.0, 11.0);
        let tip_w = u(rng, 3.0, 4.0);
        let g = u(rng, 5.0, 8.0);
        b.plate("joint", [0.5 * jl, 0.0], jl, 2.0 * wb, t + 0.5);
        let arm = [[jl - 2.0, 0.5 * wb], [0.55 * l, 0.25 * (wb + g) + 0.5], [l, 0.5 * g + 0.5 * tip_w]];
        forceps_arms(&mut b, &arm, wb, tip_w, t);
        for s in [1.0, -1.0] {
            let a = lerp2(arm[0], arm[1], 0.55);
            b.bar_z("grip", [a[0] - 11.0, s * a[1]], [a[0] + 11.0, s * a[1]], 0.8 * wb, t - 1.0, 1.5, 0.0);
        }
        Design::finish_teeth(&mut b, l, g, t);
        Design { b, grasp: ([jl + 12.0, 0.0], "arms", FRAC_PI_2) }
    } else {
        // Adson: a broad flat grip that steps down to a long fine tip.
        let l = u(rng, 118.0, 126.0);
        let wb = u(rng, 11.5, 13.0);
        let tip_w = u(rng, 2.0, 2.6);
        let g = u(rng, 4.0, 6.0);
        b.plate("joint", [0.5 * jl, 0.0], jl, 2.0 * wb, t + 0.5);
        let xs = 0.52 * l;
        for s in [1.0, -1.0] {
            let y0 = s * 0.5 * wb;
            let y1 = s * (0.5 * g + 0.5 * wb * 0.9);
            b.poly("arm", &[[jl - 2.0, y0], [xs, y1]], wb, 0.9 * wb, t);
            let y2 = s * (0.5 * g + 0.5 * tip_w + 0.6);
            b.poly("arm", &[[xs - 1.0, s * (0.5 * g + 2.0)], [xs + 10.0, y2]], 4.0, tip_w + 0.6, t);
            b.poly("arm", &[[xs + 9.0, y2], [l, s * (0.5 * g + 0.5 * tip_w)]], tip_w + 0.6, tip_w, t);
            for k in 0..6 {
                let x = jl + 8.0 + 4.0 * k as f64;
                let f = (x - jl) / (xs - jl);
                let yc = (y0 + (y1 - y0) * f).abs();
                b.bar_z("grip", [x, s * (yc - 0.35 * wb)], [x, s * (yc + 0.35 * wb)], 1.6, t - 1.0, 1.5, 0.0);
            }
        }
        Design::finish_teeth(&mut b, l, g, t);
        Design { b, grasp: ([jl + 14.0, 0.0], "arms", FRAC_PI_2) }
    }
}

impl Design {
    /// Rat teeth at the tips of a forceps (1 on one arm, 2 on the other), pointing inwards.
    fn finish_teeth(b: &mut Builder, tip_x: f64, g: f64, t: f64) {
        let y_edge = 0.5 * g;
        b.bar("teeth", [tip_x - 1.0, y_edge + 0.3], [tip_x - 1.0, 0.3], 1.6, t);
        b.bar("teeth", [tip_x - 4.0, -y_edge - 0.3], [tip_x - 4.0, -0.3], 1.6, t);
        b.bar("teeth", [tip_x + 2.0 - 1.0, -y_edge - 0.3], [tip_x + 1.0, -0.3], 1.6, t);
    }
}

/// Parameters of the back half shared by ring-handled instruments.
struct Rings {
    rx: f64,
    ry: f64,
    ry2: f64,
    rw: f64,
    rot: f64,
    gap: f64,
    ws: f64,
    ts: f64,
    lock_x: f64,
    ll: f64,
    lw: f64,
    tl: f64,
    ratchet: bool,
}

/// Where to pinch a ring-handled tool: across the box lock, moved back towards the centre
/// of mass (the rings are heavy) as far as the lock's back edge, where the pads also take
/// the converging shanks.
fn lock_grasp(b: &Builder, p: &Rings) -> [f64; 2] {
    let com = b.com_xy()[0];
    [r2(com.clamp(p.lock_x - 0.5 * p.ll, p.lock_x)), 0.0]
}

/// Rings, shanks, box lock and pivot screw. Returns the x where the jaws/blades start.
fn ringed(b: &mut Builder, p: &Rings) -> f64 {
    let cx = p.rx + p.rw;
    let radii = [p.ry, p.ry2];
    let mut fronts = [[0.0; 2]; 2];
    for (i, s) in [1.0f64, -1.0].into_iter().enumerate() {
        let ry = radii[i];
        let c = [cx, s * (ry + p.rw + 0.5 * p.gap)];
        let rot = -s * p.rot;
        b.ring("ring", c, p.rx, ry, rot, p.rw, 8);
        fronts[i] = [c[0] + 0.85 * p.rx * rot.cos(), c[1] + 0.85 * p.rx * rot.sin()];
    }
    let back = p.lock_x - 0.5 * p.ll;
    for (i, s) in [1.0f64, -1.0].into_iter().enumerate() {
        let mid = [0.5 * (fronts[i][0] + back), s * (0.3 * p.lw + 1.5)];
        b.poly("shank", &[fronts[i], mid, [back + 1.0, s * 0.25 * p.lw]], p.ws, p.ws * 0.9, p.ts);
        if p.ratchet {
            let x = fronts[i][0] + 9.0;
            let f = (x - fronts[i][0]) / (mid[0] - fronts[i][0]);
            let y = fronts[i][1] + (mid[1] - fronts[i][1]) * f;
            b.bar("ratchet", [x, y], [x + 2.0, s * 0.6], 3.0, p.ts);
            b.bar("ratchet", [x + 1.0, s * 0.6], [x + 6.0, s * 0.6], 2.0, p.ts);
        }
    }
    b.plate("box_lock", [p.lock_x, 0.0], p.ll, p.lw, p.tl);
    b.stud("screw", [p.lock_x, 0.0], 0.3 * p.lw, p.tl - 0.8, 1.5);
    p.lock_x + 0.5 * p.ll - 1.0
}

fn scissors(rng: &mut ChaCha8Rng, metz: bool, unseen: bool) -> Design {
    let mut b = Builder::default();
    let mut p = Rings {
        rx: u(rng, 8.5, 10.0),
        ry: u(rng, 7.5, 8.8),
        ry2: 0.0,
        rw: u(rng, 1.6, 1.95),
        rot: u(rng, 0.1, 0.25),
        gap: u(rng, 1.5, 3.0),
        ws: u(rng, 4.5, 5.5),
        ts: u(rng, 3.0, 3.4),
        lock_x: 0.0,
        ll: u(rng, 10.0, 12.0),
        lw: u(rng, 8.0, 9.5),
        tl: u(rng, 4.0, 4.6),
        ratchet: false,
    };
    p.ry2 = p.ry;
    let (w0, w1, tb);
    let pts: Vec<[f64; 2]>;
    if !metz {
        let l = u(rng, 150.0, 175.0);
        p.lock_x = r2(u(rng, 0.56, 0.6) * l);
        w0 = u(rng, 9.0, 11.0);
        w1 = u(rng, 4.0, 5.5);
        tb = u(rng, 3.0, 3.5);
        if unseen {
            p.ry2 = r2(p.ry * 1.35);
        }
        let x0 = ringed(&mut b, &p);
        let bl = l - 2.5 - x0;
        pts = if unseen {
            arc([x0, 0.0], 0.0, bl / 0.5, 0.5, 4)
        } else {
            vec![[x0, 0.0], [x0 + 0.5 * bl, 0.0], [x0 + bl, 0.0]]
        };
    } else {
        let l = if unseen { u(rng, 200.0, 215.0) } else { u(rng, 175.0, 200.0) };
        p.lock_x = r2(u(rng, 0.7, 0.73) * l);
        p.ws = u(rng, 3.8, 4.4);
        p.ll = u(rng, 9.0, 10.5);
        p.lw = u(rng, 7.0, 8.0);
        w0 = u(rng, 7.0, 8.0);
        w1 = u(rng, 2.6, 3.2);
        tb = u(rng, 2.8, 3.2);
        if unseen {
            p.rx = r2(p.rx * 1.3);
            p.ry = r2(p.ry * 0.8);
            p.ry2 = p.ry;
            p.rot = r2(p.rot + 0.25);
        } else {
            p.ry = r2(p.rx * 0.95);
            p.ry2 = p.ry;
        }
        let x0 = ringed(&mut b, &p);
        let bl = l - 2.0 - x0;
        pts = if unseen {
            // Straight, then kinked by ~35 degrees.
            let k = 0.55 * bl;
            let a = u(rng, 0.55, 0.65);
            vec![[x0, 0.0], [x0 + k, 0.0], [x0 + k + (bl - k) * a.cos(), (bl - k) * a.sin()]]
        } else {
            let turn = u(rng, 0.18, 0.3);
            let mut v = vec![[x0, 0.0]];
            v.extend(arc([x0 + 0.3 * bl, 0.0], 0.0, 0.7 * bl / turn, turn, 3));
            v
        };
    }
    b.poly("blade", &pts, w0, w1, tb);
    let tip = *pts.last().unwrap();
    let n = pts.len();
    let h = (tip[1] - pts[n - 2][1]).atan2(tip[0] - pts[n - 2][0]);
    b.bulb("tip", tip, 2.5, 0.5 * w1, 0.5 * tb, h);
    let g = lock_grasp(&b, &p);
    Design { b, grasp: (g, "box_lock", FRAC_PI_2) }
}

fn hemostat(rng: &mut ChaCha8Rng, unseen: bool, variant: usize) -> Design {
    let mut b = Builder::default();
    let mut p = Rings {
        rx: u(rng, 8.0, 9.5),
        ry: u(rng, 7.0, 8.0),
        ry2: 0.0,
        rw: u(rng, 1.6, 1.9),
        rot: u(rng, 0.12, 0.3),
        gap: u(rng, 2.0, 4.0),
        ws: u(rng, 4.2, 5.0),
        ts: u(rng, 3.0, 3.4),
        lock_x: 0.0,
        ll: u(rng, 9.0, 11.0),
        lw: u(rng, 7.0, 8.5),
        tl: u(rng, 4.2, 4.8),
        ratchet: true,
    };
    p.ry2 = p.ry;
    let (l, w0, w1, tj);
    let pts: Vec<[f64; 2]>;
    if !unseen {
        l = u(rng, 135.0, 160.0);
        p.lock_x = r2(u(rng, 0.64, 0.68) * l);
        w0 = u(rng, 4.5, 5.5);
        w1 = u(rng, 2.0, 2.6);
        tj = u(rng, 3.5, 4.0);
        let x0 = ringed(&mut b, &p);
        let jl = l - 1.5 - x0;
        pts = if variant == 0 {
            vec![[x0, 0.0], [x0 + 0.5 * jl, 0.0], [x0 + jl, 0.0]]
        } else {
            let turn = u(rng, 0.3, 0.45);
            let mut v = vec![[x0, 0.0]];
            v.extend(arc([x0 + 0.4 * jl, 0.0], 0.0, 0.6 * jl / turn, turn, 3));
            v
        };
    } else {
        // Mixter: long slender jaws bent through nearly a right angle.
        l = u(rng, 180.0, 195.0);
        p.lock_x = r2(u(rng, 0.62, 0.65) * l);
        p.rx = r2(p.rx * 1.1);
        w0 = u(rng, 4.5, 5.0);
        w1 = u(rng, 2.2, 2.6);
        tj = u(rng, 3.4, 3.8);
        let x0 = ringed(&mut b, &p);
        let jl = l - 8.0 - x0;
        let rad = u(rng, 9.0, 11.0);
        let mut v = vec![[x0, 0.0]];
        v.extend(arc([x0 + jl, 0.0], 0.0, rad, 1.45, 3));
        let e = *v.last().unwrap();
        v.push([e[0] + 5.0 * (1.45f64).cos(), e[1] + 5.0 * (1.45f64).sin()]);
        pts = v;
    }
    b.poly("jaw", &pts, w0, w1, tj);
    let g = lock_grasp(&b, &p);
    Design { b, grasp: (g, "box_lock", FRAC_PI_2) }
}

fn needle_holder(rng: &mut ChaCha8Rng, unseen: bool) -> Design {
    let mut b = Builder::default();
    if !unseen {
        let l = u(rng, 150.0, 180.0);
        let jl = u(rng, 24.0, 30.0);
        let mut p = Rings {
            rx: u(rng, 8.5, 10.0),
            ry: u(rng, 7.5, 8.5),
            ry2: 0.0,
            rw: u(rng, 1.8, 2.1),
            rot: u(rng, 0.1, 0.25),
            gap: u(rng, 2.0, 3.5),
            ws: u(rng, 5.0, 6.0),
            ts: u(rng, 3.5, 4.0),
            lock_x: 0.0,
            ll: u(rng, 11.0, 13.0),
            lw: u(rng, 10.0, 11.5),
            tl: u(rng, 5.5, 6.2),
            ratchet: true,
        };
        p.ry2 = p.ry;
        p.lock_x = r2(l - jl - 0.5 * p.ll);
        let x0 = ringed(&mut b, &p);
        let w0 = u(rng, 7.0, 8.0);
        let w1 = u(rng, 4.5, 5.5);
        let tj = u(rng, 4.5, 5.0);
        b.taper("jaw", [x0, 0.0], [l - 1.5, 0.0], w0, w1, tj, 3);
        b.bulb("tip", [l - 1.5, 0.0], 1.5, 0.5 * w1, 0.5 * tj, 0.0);
        let g = lock_grasp(&b, &p);
    Design { b, grasp: (g, "box_lock", FRAC_PI_2) }
    } else {
        // Castroviejo: two bowed spring arms, a latch, a small pivot and short fine jaws.
        let l = u(rng, 140.0, 152.0);
        let w = u(rng, 6.5, 7.5);
        let t = u(rng, 2.5, 2.8);
        let bow = u(rng, 6.0, 8.0);
        let lock_x = r2(0.8 * l);
        b.plate("joint", [6.0, 0.0], 12.0, 2.0 * w, t);
        for s in [1.0, -1.0] {
            let arm = [[10.0, s * 0.5 * w], [0.45 * l, s * (0.5 * w + bow)], [lock_x - 5.0, s * 2.0]];
            b.poly("arm", &arm, w, 0.7 * w, t);
            for k in 0..6 {
                let x = 0.3 * l + 4.0 * k as f64;
                let f = (x - 10.0) / (0.45 * l - 10.0);
                let yc = 0.5 * w + bow * f;
                b.bar_z("grip", [x, s * (yc - 0.3 * w)], [x, s * (yc + 0.3 * w)], 1.6, t - 1.0, 1.5, 0.0);
            }
        }
        b.bar("latch", [0.62 * l, 0.5 * w + 0.6 * bow], [0.66 * l, -0.5 * w - 0.6 * bow], 2.0, t);
        b.plate("box_lock", [lock_x, 0.0], 9.0, 6.0, 3.6);
        b.stud("screw", [lock_x, 0.0], 1.8, 2.8, 1.5);
        let turn = u(rng, 0.2, 0.35);
        let mut pts = vec![[lock_x + 3.5, 0.0]];
        pts.extend(arc([lock_x + 10.0, 0.0], 0.0, (l - lock_x - 10.0) / turn, turn, 2));
        b.poly("jaw", &pts, 3.6, 1.8, 3.0);
        Design { b, grasp: ([0.62 * l, 0.0], "arms", FRAC_PI_2) }
    }
}

fn retractor(rng: &mut ChaCha8Rng, unseen: bool) -> Design {
    let mut b = Builder::default();
    if !unseen {
        // Senn: three-prong rake at the back, flat blade at the front.
        let l = u(rng, 155.0, 170.0);
        let w = u(rng, 8.0, 10.0);
        let t = u(rng, 2.5, 3.0);
        let spread = u(rng, 5.0, 6.5);
        b.bar("handle", [22.0, 0.0], [l - 20.0, 0.0], w, t);
        for k in 0..4 {
            let x = 0.45 * l + 4.0 * k as f64;
            b.bar_z("grip", [x, -0.5 * w + 1.0], [x, 0.5 * w - 1.0], 1.6, t - 1.0, 1.5, 0.0);
        }
        b.bar("rake", [22.0, -spread - 2.0], [22.0, spread + 2.0], 4.0, 2.4);
        for k in [-1.0, 0.0, 1.0] {
            let y = k * spread;
            b.rod("prong", [22.0, y], [4.0, 1.3 * y], 1.1);
            b.rod("prong", [4.0, 1.3 * y], [0.0, 1.3 * y + 2.5], 1.1);
        }
        let bw = u(rng, 11.0, 13.0);
        b.bar("blade", [l - 21.0, 0.0], [l - 2.0, 0.0], bw, 2.0);
        b.bar("lip", [l - 1.5, -0.5 * bw], [l - 1.5, 0.5 * bw], 3.0, 2.4);
        Design { b, grasp: ([0.5 * l, 0.0], "handle", FRAC_PI_2) }
    } else {
        // Army-Navy: open window handle with a blade at each end, different sizes.
        let l = u(rng, 200.0, 215.0);
        let hw = u(rng, 16.0, 19.0);
        let t = u(rng, 2.5, 2.8);
        let (x1, x2) = (0.3 * l, 0.7 * l);
        for s in [1.0, -1.0] {
            b.bar("handle", [x1, s * (0.5 * hw - 2.0)], [x2, s * (0.5 * hw - 2.0)], 4.0, t);
        }
        b.bar("handle", [x1 - 2.0, -0.5 * hw], [x1 - 2.0, 0.5 * hw], 4.0, t);
        b.bar("handle", [x2 + 2.0, -0.5 * hw], [x2 + 2.0, 0.5 * hw], 4.0, t);
        let (bw1, bw2) = (u(rng, 18.0, 20.0), u(rng, 24.0, 26.0));
        b.bar("neck", [x1 - 4.0, 0.0], [16.0, 0.0], 10.0, 2.2);
        b.bar("blade", [0.0, 0.0], [18.0, 0.0], bw1, 2.0);
        b.bar("neck", [x2 + 4.0, 0.0], [l - 22.0, 0.0], 12.0, 2.2);
        b.bar("blade", [l - 24.0, 0.0], [l, 0.0], bw2, 2.0);
        Design { b, grasp: ([0.5 * l, 0.0], "handle", FRAC_PI_2) }
    }
}

fn probe(rng: &mut ChaCha8Rng, unseen: bool) -> Design {
    let mut b = Builder::default();
    if !unseen {
        let l = u(rng, 130.0, 160.0);
        let hl = r2(0.28 * l);
        let r = u(rng, 1.0, 1.25);
        b.ring("eye", [5.0, 0.0], 4.0, 3.2, 0.0, 1.0, 6);
        b.taper("handle", [8.0, 0.0], [8.0 + hl, 0.0], u(rng, 5.5, 6.5), 4.0, u(rng, 2.0, 2.4), 2);
        b.rod("shaft", [6.0 + hl, 0.0], [l - 2.0, 0.0], r);
        b.bulb("bulb", [l - 2.0, 0.0], 2.0, 1.8, 1.6, 0.0);
        Design { b, grasp: ([8.0 + 0.5 * hl, 0.0], "handle", FRAC_PI_2) }
    } else {
        let l = u(rng, 160.0, 175.0);
        let r = u(rng, 1.1, 1.3);
        let a = u(rng, 0.3, 0.4);
        let s = 0.3 * l;
        let p0 = [2.0, 0.0];
        let p1 = [p0[0] + s, 0.0];
        let p2 = [p1[0] + 0.2 * l * a.cos(), 0.2 * l * a.sin()];
        let p3 = [p2[0] + 0.2 * l * (-a).cos() + 0.0, p2[1] + 0.2 * l * (-a).sin()];
        let p4 = [l - 2.0, p3[1]];
        b.plate("spatula", [0.5 * (p0[0] + p1[0]) + 6.0, 0.0], 0.6 * s, 7.0, 2.2);
        for (a, c) in [(p0, p1), (p1, p2), (p2, p3), (p3, p4)] {
            b.rod("shaft", a, c, r);
        }
        b.bulb("bulb", p0, 1.9, 1.9, 1.6, 0.0);
        b.bulb("bulb", p4, 1.9, 1.9, 1.6, 0.0);
        Design { b, grasp: ([0.5 * (p0[0] + p1[0]) + 6.0, 0.0], "spatula", FRAC_PI_2) }
    }
}
