# Task: tasks/00-pick-and-place.toml
# Expect: met
# Numbers as bools and bools as numbers: is_holding() in arithmetic and conditions, a
# count of placed bricks summed from bools, a height scaled by a bool.
SAFE_DISTANCE = 0.3
placed = []


def above(p, lift=True):
    return [p[0], p[1], p[2] + SAFE_DISTANCE * lift, p[3], p[4], p[5]]


check_gripper()
for order, name in enumerate(("brick_1", "brick_2", "brick_3"), 1):
    pick = get_pick_position(name)
    move_to(above(pick))
    move_to(above(pick, lift=False))
    close_gripper()
    if not is_holding():
        raise RuntimeError(f"lost {name}")
    move_to(above(pick))
    place = get_place_position(order, name)
    move_to(above(place))
    move_to(above(place, False))
    open_gripper()
    placed.append(not is_holding())
    move_to(above(place))
go_home()
print("placed", sum(placed), "of", len(placed), "holding:", int(is_holding()))
