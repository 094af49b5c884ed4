# Task: tasks/01-brick-wall.toml
# Expect: met
# Slicing the names into rows of four, flattening with a nested comprehension, and
# negative indices and steps on the poses.
SAFE_DISTANCE = 0.3
names = [f"brick_{i}" for i in range(1, 13)]
rows = [names[i:i + 4] for i in range(0, len(names), 4)]
order = [name for row in rows for name in row]
assert order == names and order[::-1][0] == "brick_12" and rows[-1][-1] == names[-1]


def above(p):
    head, tail = p[:-4], p[-3:]
    return head + [p[-4] + SAFE_DISTANCE] + tail


check_gripper()
for step, name in enumerate(order, 1):
    pick = get_pick_position(name)
    move_to(above(pick))
    move_to(pick)
    close_gripper()
    move_to(above(pick))
    place = get_place_position(step, name)
    move_to(above(place))
    move_to(place)
    open_gripper()
    move_to(above(place))
print("rows:", [len(r) for r in rows], "first of each:", [r[0] for r in rows])
go_home()
