# Task: tasks/01-brick-wall.toml
# Expect: met
# Sets for bookkeeping: the bricks still to lay iterated as sorted(set) with a key,
# membership tests, set difference and equality at the end.
SAFE_DISTANCE = 0.3
remaining = {f"brick_{i}" for i in range(1, 13)}
done = set()


def number_of(name):
    return int(name.split("_")[1])


def above(p):
    return [p[0], p[1], p[2] + SAFE_DISTANCE, p[3], p[4], p[5]]


check_gripper()
for name in sorted(remaining, key=number_of):
    if name in done:
        continue
    pick = get_pick_position(name)
    move_to(above(pick))
    move_to(pick)
    close_gripper()
    move_to(above(pick))
    place = get_place_position(number_of(name), name)
    move_to(above(place))
    move_to(place)
    open_gripper()
    move_to(above(place))
    done.add(name)

assert done == remaining and not (remaining - done)
go_home()
print("laid:", ", ".join(sorted(done, key=number_of)))
