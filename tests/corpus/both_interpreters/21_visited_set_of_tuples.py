# Task: tasks/00-pick-and-place.toml
# Expect: met
# A set of rounded pose tuples (tuple of a generator) to skip a pose already visited,
# membership by value, and a frozenset of the names handled.
SAFE_DISTANCE = 0.3
visited = set()


def key(pose):
    return tuple(round(v, 3) for v in pose)


def visit(pose):
    if key(pose) in visited:
        return False
    move_to(pose)
    visited.add(key(pose))
    return True


def above(p):
    return [p[0], p[1], p[2] + SAFE_DISTANCE, p[3], p[4], p[5]]


check_gripper()
handled = frozenset(["brick_1", "brick_2", "brick_3"])
for order, name in enumerate(sorted(handled), 1):
    pick = get_pick_position(name)
    visit(above(pick))
    visit(pick)
    close_gripper()
    move_to(above(pick))
    place = get_place_position(order, name)
    visit(above(place))
    visit(place)
    open_gripper()
    move_to(above(place))
go_home()
print(len(visited), "poses visited;", "brick_2" in handled, "brick_9" in handled)
