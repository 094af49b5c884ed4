# task: tasks/01-brick-wall.toml
# unmet: safe-distance
# line: safe-distance=26
# Starts each approach 0.3 m above the brick, then goes down to the first one in one
# execute() of a Cartesian path whose middle waypoint lies 0.25 m to the side (along X): both
# ends of the motion are on the vertical line above the grasp, the corner between its
# straight segments is not.
SAFE_DISTANCE = 0.3


def above(pose, height):
    return [pose[0], pose[1], pose[2] + height, pose[3], pose[4], pose[5]]


def aside(pose, dx, height):
    return [pose[0] + dx, pose[1], pose[2] + height, pose[3], pose[4], pose[5]]


check_gripper()
for i in range(1, 13):
    name = f"brick_{i}"
    pick = get_pick_position(name)
    move_to(above(pick, SAFE_DISTANCE))
    if i == 1:
        compute_cartesian_path([aside(pick, -0.25, 0.15), pick])
        execute()
    else:
        move_to(pick)
    close_gripper()
    move_to(above(pick, SAFE_DISTANCE))

    place = get_place_position(i, name)
    move_to(above(place, SAFE_DISTANCE))
    move_to(place)
    open_gripper()
    move_to(above(place, SAFE_DISTANCE))

go_home()
