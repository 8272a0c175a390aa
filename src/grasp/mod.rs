//! Grasp synthesis: per-pixel grasp maps from a source (the oracle or a network), the chosen
//! grasp, and its place in the world.
pub mod colour_seg;
pub mod maps;
pub mod oracle;
pub mod placement;
pub mod select;
pub mod world_grasp;
pub mod source;
pub mod workspace;
