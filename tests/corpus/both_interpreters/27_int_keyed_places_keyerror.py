# Task: tasks/00-pick-and-place.toml
# Expect: not met
# Place poses in a dict keyed by assembly order (ints), one order too many: KeyError 4,
# uncaught, after three bricks.
SAFE_DISTANCE = 0.3
names = {1: "brick_1", 2: "brick_2", 3: "brick_3"}
places = {order: get_place_position(order, name) for order, name in names.items()}


def above(p):
    return [p[0], p[1], p[2] + SAFE_DISTANCE, p[3], p[4], p[5]]


check_gripper()
for order in range(1, len(places) + 2):
    name = names.get(order, "brick_3")
    pick = get_pick_position(name)
    move_to(above(pick))
    move_to(pick)
    close_gripper()
    move_to(above(pick))
    place = places[order]
    move_to(above(place))
    move_to(place)
    open_gripper()
    move_to(above(place))
go_home()
