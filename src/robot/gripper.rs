//! The Robotiq 2F-85 as `models/ur5_2f85.xml` builds it (published facts: 85 mm stroke, pads
//! 22 mm wide × 19 mm tall × 8 mm thick, TCP at the pads' centre). The oracle, the pad fit
//! and the controller all read them from here.

/// Stroke: the opening between the pads fully open, metres.
pub const MAX_OPENING: f64 = 0.085;
/// Pad thickness along the closing direction, metres.
pub const PAD_THICKNESS: f64 = 0.008;
/// Pad width across the closing direction, metres.
pub const PAD_WIDTH: f64 = 0.022;
/// Pad height along the approach, metres; the TCP sits at its middle.
pub const PAD_HEIGHT: f64 = 0.019;
/// Gap left between the pads' lower edges and the surface under them when closing, metres.
pub const PAD_CLEARANCE: f64 = 0.0003;
/// TCP height above the surface under the pads when closing: half a pad plus the clearance.
pub const GRASP_TCP_ABOVE_FLOOR: f64 = PAD_HEIGHT / 2.0 + PAD_CLEARANCE;
