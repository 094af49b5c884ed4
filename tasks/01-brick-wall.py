# Reference program for tasks/01-brick-wall.toml: the paper's first version, with the
# home move and the gripper check inside the loop.
SAFE_DISTANCE = 0.3


def above(pose, height):
    return [pose[0], pose[1], pose[2] + height, pose[3], pose[4], pose[5]]


for i in range(1, 13):
    name = f"brick_{i}"
    go_home()
    check_gripper()

    pick = get_pick_position(name)
    move_to(above(pick, SAFE_DISTANCE))
    move_to(pick)
    close_gripper()
    move_to(above(pick, SAFE_DISTANCE))

    place = get_place_position(i, name)
    move_to(above(place, SAFE_DISTANCE))
    move_to(place)
    open_gripper()
    move_to(above(place, SAFE_DISTANCE))

go_home()
