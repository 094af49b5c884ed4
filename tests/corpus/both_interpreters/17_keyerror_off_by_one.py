# Task: tasks/01-brick-wall.toml
# Expect: not met
# A dict of pick poses looked up with an off-by-one name: KeyError, uncaught, after
# the first brick.
SAFE_DISTANCE = 0.3
picks = {f"brick_{i}": get_pick_position(f"brick_{i}") for i in range(1, 13)}


def above(p):
    return [*p[:2], p[2] + SAFE_DISTANCE, *p[3:]]


check_gripper()
for i in range(12):
    name = f"brick_{i + 1}"
    pick = picks[name] if i == 0 else picks[f"brick_{i + 13}"]
    move_to(above(pick))
    move_to(pick)
    close_gripper()
    move_to(above(pick))
    place = get_place_position(i + 1, name)
    move_to(above(place))
    move_to(place)
    open_gripper()
    move_to(above(place))
go_home()
