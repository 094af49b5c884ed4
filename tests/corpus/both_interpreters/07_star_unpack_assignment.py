# Task: tasks/00-pick-and-place.toml
# Expect: met
# Star-unpacking assignment x, y, z, *rpy = pose and poses rebuilt as [x, y, z, *rpy].
SAFE_DISTANCE = 0.3


def pick_and_place(order, name):
    x, y, z, *rpy = get_pick_position(name)
    move_to([x, y, z + SAFE_DISTANCE, *rpy])
    move_to([x, y, z, *rpy])
    close_gripper()
    move_to([x, y, z + SAFE_DISTANCE, *rpy])
    px, py, pz, *prpy = get_place_position(order, name)
    move_to([px, py, pz + SAFE_DISTANCE, *prpy])
    move_to([px, py, pz, *prpy])
    open_gripper()
    move_to([px, py, pz + SAFE_DISTANCE, *prpy])
    return (px, py, pz)


check_gripper()
placed = [pick_and_place(order, name) for order, name in zip((1, 2, 3), ("brick_1", "brick_2", "brick_3"))]
first, *rest = placed
print("first at", tuple(round(c, 2) for c in first), "then", len(rest), "more")
go_home()
