# Task: tasks/00-pick-and-place.toml
# Expect: not met
# dict.get() with a misspelt key gives None, and None goes where a pose goes (uncaught).
SAFE_DISTANCE = 0.3
names = ["brick_1", "brick_2", "brick_3"]
picks = {name: get_pick_position(name) for name in names}
places = {name: get_place_position(i, name) for i, name in enumerate(names, 1)}


def above(p):
    return [p[0], p[1], p[2] + SAFE_DISTANCE, p[3], p[4], p[5]]


check_gripper()
for name in names:
    pick = picks.get(name)
    move_to(above(pick))
    move_to(pick)
    close_gripper()
    move_to(above(pick))
    place = places.get(name.replace("_", " "))
    move_to(place)
    open_gripper()
go_home()
