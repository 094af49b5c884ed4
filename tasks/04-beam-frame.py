# Reference program for tasks/04-beam-frame.toml.
SAFE_DISTANCE = 0.3
BEAMS = ["long_beam_1", "long_beam_2", "short_beam_1", "short_beam_2"]


def above(pose, height):
    return [pose[0], pose[1], pose[2] + height, pose[3], pose[4], pose[5]]


check_gripper()
for step, name in enumerate(BEAMS, start=1):
    pick = get_pick_position(name)
    move_to(above(pick, SAFE_DISTANCE))
    move_to(pick)
    close_gripper()
    move_to(above(pick, SAFE_DISTANCE))

    # The place position carries the yaw of the beam's side of the frame.
    place = get_place_position(step, name)
    move_to(above(place, SAFE_DISTANCE))
    move_to(place)
    open_gripper()
    move_to(above(place, SAFE_DISTANCE))

go_home()
