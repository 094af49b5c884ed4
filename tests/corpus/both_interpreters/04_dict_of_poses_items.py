# Task: tasks/01-brick-wall.toml
# Expect: met
# A dict of names to (pick, place) built by a comprehension, walked with .items() and
# nested unpacking in enumerate().
SAFE = 0.3
names = [f"brick_{i}" for i in range(1, 13)]
plan = {name: (get_pick_position(name), get_place_position(i, name)) for i, name in enumerate(names, 1)}


def hover(pose):
    x, y, z, yaw, pitch, roll = pose
    return [x, y, z + SAFE, yaw, pitch, roll]


check_gripper()
for step, (name, (pick, place)) in enumerate(plan.items(), start=1):
    move_to(hover(pick))
    move_to(pick)
    close_gripper()
    move_to(hover(pick))
    move_to(hover(place))
    move_to(place)
    open_gripper()
    move_to(hover(place))
    print(f"step {step:2d}: {name}")
go_home()
print(sorted(plan)[:3], len(plan))
