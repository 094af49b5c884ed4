# Task: tasks/01-brick-wall.toml
# Expect: met
# zip(*poses) to transpose the places into columns, min/max per axis, rows grouped by
# height in a dict of lists, then laid row by row in order.
SAFE_DISTANCE = 0.3
names = ["brick_%d" % i for i in range(1, 13)]
places = [get_place_position(i, n) for i, n in enumerate(names, 1)]
xs, ys, zs, *_ = zip(*places)
print("wall spans x %.2f..%.2f, z %.2f..%.2f" % (min(xs), max(xs), min(zs), max(zs)))

rows = {}
for order, (name, place) in enumerate(zip(names, places), 1):
    rows.setdefault(round(place[2], 2), []).append((order, name, place))


def above(p):
    return list(p[:2]) + [p[2] + SAFE_DISTANCE] + list(p[3:])


check_gripper()
for height in sorted(rows):
    for order, name, place in rows[height]:
        pick = get_pick_position(name)
        move_to(above(pick))
        move_to(pick)
        close_gripper()
        move_to(above(pick))
        move_to(above(place))
        move_to(place)
        open_gripper()
        move_to(above(place))
    print("row at z=%.2f: %d bricks" % (height, len(rows[height])))
go_home()
