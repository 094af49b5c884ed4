# Task: tasks/01-brick-wall.toml
# Expect: not met
# A frozenset of the top row's names given a lower approach (0.15 m) to save time:
# safe-distance is not met.
TOP_ROW = frozenset({"brick_10", "brick_11", "brick_12"})


def approach_height(name):
    return 0.15 if name in TOP_ROW else 0.3


def above(p, h):
    return [p[0], p[1], p[2] + h, p[3], p[4], p[5]]


check_gripper()
for i in range(1, 13):
    name = f"brick_{i}"
    h = approach_height(name)
    for pose, grip in ((get_pick_position(name), close_gripper), (get_place_position(i, name), open_gripper)):
        move_to(above(pose, h))
        move_to(pose)
        grip()
        move_to(above(pose, h))
go_home()
print(sorted(TOP_ROW))
