# task: tasks/08-vault-leaves.toml
# unmet: drawing-out
# line: drawing-out=30
# Builds the vault, but with the sign of the drawing-out turned round: every brick is
# drawn 3 cm towards the other leaf, into the cavity, and pushed back, not away from it.
SAFE_DISTANCE = 0.3
DRAW_OUT = 0.03


def shifted(pose, dy, dz):
    return [pose[0], pose[1] + dy, pose[2] + dz, pose[3], pose[4], pose[5]]


check_gripper()
for i in range(1, 9):
    name = f"brick_{i}"
    pick = get_pick_position(name)
    move_to(shifted(pick, 0, SAFE_DISTANCE))
    move_to(pick)
    close_gripper()
    move_to(shifted(pick, 0, SAFE_DISTANCE))

    place = get_place_position(i, name)
    # Front bricks (odd steps) draw out towards the back, back bricks towards the front.
    away = DRAW_OUT if i % 2 == 1 else -DRAW_OUT
    move_to(shifted(place, 0, SAFE_DISTANCE))
    move_to(place)
    move_to(shifted(place, away, 0))
    move_to(place)
    open_gripper()
    move_to(shifted(place, 0, SAFE_DISTANCE))

go_home()
