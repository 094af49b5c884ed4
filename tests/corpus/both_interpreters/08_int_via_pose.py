# Task: tasks/00-pick-and-place.toml
# Expect: met
# Poses with ints where floats go: a via point written as [2, 0, 1, 0, 0, 0] between the
# tables, and rounded poses.
SAFE_DISTANCE = 0.3
VIA = [2, 0, 1, 0, 0, 0]


def above(p):
    return [round(v, 6) for v in p[:2]] + [p[2] + SAFE_DISTANCE] + list(p[3:])


check_gripper()
for order in 1, 2, 3:
    name = "brick_" + str(order)
    pick = get_pick_position(name)
    move_to(above(pick))
    move_to(pick)
    close_gripper()
    move_to(above(pick))
    move_to(VIA)
    place = get_place_position(order, name)
    move_to(above(place))
    move_to(place)
    open_gripper()
    move_to(above(place))
go_home()
