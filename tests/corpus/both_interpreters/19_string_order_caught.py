# Task: tasks/00-pick-and-place.toml
# Expect: not met
# An assembly order as a string ("1"), refused and caught, then retried as int(): the
# program finishes, the refusals count.
SAFE_DISTANCE = 0.3
plan = [("1", "brick_1"), ("2", "brick_2"), ("3", "brick_3")]


def place_pose(order, name):
    try:
        return get_place_position(order, name)
    except ValueError as error:
        print(error)
        return get_place_position(int(order), name)


def above(p):
    return [p[0], p[1], p[2] + SAFE_DISTANCE] + p[3:]


check_gripper()
for order, name in plan:
    pick = get_pick_position(name)
    move_to(above(pick))
    move_to(pick)
    close_gripper()
    move_to(above(pick))
    place = place_pose(order, name)
    move_to(above(place))
    move_to(place)
    open_gripper()
    move_to(above(place))
go_home()
