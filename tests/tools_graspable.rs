//! Every tool type is graspable by the real UR5 + 2F-85: a scripted search over grasp poses
//! around the tool's grasp hint (graspsim::trial::graspable) finds one where the gripper lifts
//! the tool 10 cm and holds it 2 s by contact and friction.
use graspsim::trial::graspable::find_grasp;

#[test]
fn every_tool_type_is_graspable_by_the_2f85() {
    let mut failed = Vec::new();
    for tool in graspsim::tools::builtin_catalog().into_iter().filter(|t| t.name.ends_with("_s01")) {
        if find_grasp(&tool, 1).unwrap().is_none() {
            failed.push(tool.name.clone());
        }
    }
    assert!(failed.is_empty(), "no grasp found for {failed:?}");
}
