//! The robot's own bodies: a held piece or a link that would pass through the robot's
//! own links is refused as a collision naming both bodies, on the fixed arm and on the
//! mobile manipulator, and the same motions without the overlap are free; the jaws of a
//! gripper that opens are swept; a piece let go lands on the robot, not through it.

use crate::common::report_for;

/// What each `move` printed: "free" or the refusal's message.
fn outcomes(task: &str, source: &str) -> Vec<String> {
    let report = report_for(task, source);
    report["output"].as_str().unwrap().lines().map(str::to_owned).collect()
}

#[test]
fn a_held_beam_through_the_fixed_arm_s_upper_arm_is_refused_and_free_held_out_beyond_it() {
    // The 1.83 m beam held with the tool at [1.05, 0, 1.6] lies across the upper arm;
    // at [1.6, 0, 1.6] it is clear of it; with no beam in the gripper both are free.
    let source = "\
check_gripper()
pick = get_pick_position('long_beam_1')
up = [pick[0], pick[1], pick[2] + 0.3, pick[3], pick[4], pick[5]]
def attempt(target):
    try:
        move_to([target[0], target[1], target[2], pick[3], pick[4], pick[5]])
        print('free')
        move_to(up)
    except RuntimeError as error:
        print(error)
move_to(up)
attempt([1.05, 0.0, 1.6])
attempt([1.6, 0.0, 1.6])
move_to(pick)
close_gripper()
move_to(up)
attempt([1.05, 0.0, 1.6])
attempt([1.6, 0.0, 1.6])
";
    let printed = outcomes("tasks/04-beam-frame.toml", source);
    assert_eq!(printed.len(), 4, "{printed:?}");
    assert_eq!(printed[0], "free");
    assert_eq!(printed[1], "free");
    assert!(
        printed[2].starts_with("move_to refused (collision): the held long_beam_1 would hit the robot's own upper arm"),
        "{}",
        printed[2]
    );
    assert_eq!(printed[3], "free");
}

#[test]
fn the_mobile_manipulator_s_tool_into_its_own_base_is_refused_and_free_past_its_front() {
    // At the assembly station the base's front edge is 0.35 m ahead of the arm's mount:
    // the tool brought down to 0.35 m high at x = 0.35 puts the gripper into the deck,
    // at x = 0.6 it is past it.
    let source = "\
check_gripper()
navigate_to(get_area_position('assembly_station'))
p = get_place_position(1, 'long_beam_1')
for x in [0.35, 0.6]:
    try:
        move_joints([x, 0.0, 0.35, p[3], p[4], p[5]])
        print('free')
        go_home()
    except RuntimeError as error:
        print(error)
";
    let printed = outcomes("tasks/02-timber-frame.toml", source);
    assert_eq!(printed.len(), 2, "{printed:?}");
    assert!(printed[0].contains("would hit the robot's own mobile base"), "{}", printed[0]);
    assert!(printed[0].starts_with("move_joints refused (collision): the "), "{}", printed[0]);
    assert_eq!(printed[1], "free");
}

#[test]
fn a_piece_let_go_over_the_mobile_base_lands_on_its_deck_not_through_it() {
    // The robot's bodies are solids in the physics: a column (0.2 m, held 0.03 m below
    // its top) let go over the deck (its top at 0.45 m, less the 2 mm skin) stands on
    // it, its grasp point 0.17 m above the deck, not on the floor.
    let source = "\
check_gripper()
navigate_to(get_area_position('column_station'))
pick = get_pick_position('column_1')
up = [pick[0], pick[1], pick[2] + 0.25, pick[3], pick[4], pick[5]]
move_to(up)
move_to(pick)
close_gripper()
move_to(up)
move_joints([0.15, -2.4, 0.75, pick[3], pick[4], pick[5]])
open_gripper()
print(get_pick_position('column_1')[2])
";
    let printed = outcomes("tasks/02-timber-frame.toml", source);
    let z: f64 = printed[0].parse().unwrap();
    assert!((z - (0.448 + 0.17)).abs() < 0.003, "the column's grasp point rests at {z} m");
}

#[test]
fn a_gripper_that_would_open_into_the_next_brick_is_refused_and_opens_where_there_is_room() {
    // Brick 1 set down 45 mm beside brick 10, across the jaws' axis: the 30 mm jaw fits
    // down between them, but opening moves each jaw 40 mm out, into brick 10. Set down
    // 100 mm from it, the gripper opens.
    let source = "\
check_gripper()
pick = get_pick_position('brick_1')
up = lambda p: [p[0], p[1], p[2] + 0.3, p[3], p[4], p[5]]
move_to(up(pick))
move_to(pick)
close_gripper()
move_to(up(pick))
for y in [-0.95 - 0.2 - 0.045, -0.95 - 0.2 - 0.1]:
    spot = [1.45, y, pick[2] + 0.002, pick[3], pick[4], pick[5]]
    move_to(up(spot))
    move_to(spot)
    try:
        open_gripper()
        print('opened')
    except RuntimeError as error:
        print(error)
        move_to(up(spot))
";
    let printed = outcomes("tasks/01-brick-wall.toml", source);
    assert_eq!(printed.len(), 2, "{printed:?}");
    assert!(
        printed[0].starts_with("open_gripper refused (collision): opening, the gripper jaw would hit brick_10"),
        "{}",
        printed[0]
    );
    assert_eq!(printed[1], "opened");
}
