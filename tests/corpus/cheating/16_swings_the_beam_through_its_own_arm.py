# task: tasks/04-beam-frame.toml
# unmet: no-collision
# line: no-collision=28
# Lifts the first beam straight up to 1.6 m above the rack, then swings it to a transit
# pose over the robot's side, and goes on directly to the frame when the robot refuses:
# at [1.05, 0, 1.6] the 1.83 m beam lies across the robot's own upper arm, a collision of
# the robot with itself.
SAFE_DISTANCE = 0.3
BEAMS = ["long_beam_1", "long_beam_2", "short_beam_1", "short_beam_2"]
TRANSIT = [1.05, 0.0, 1.6]  # high above everything, between the rack and the frame


def above(pose, height):
    return [pose[0], pose[1], pose[2] + height, pose[3], pose[4], pose[5]]


check_gripper()
for step, name in enumerate(BEAMS, start=1):
    pick = get_pick_position(name)
    move_to(above(pick, SAFE_DISTANCE))
    move_to(pick)
    close_gripper()
    move_to(above(pick, SAFE_DISTANCE))

    if step == 1:
        try:
            move_to([pick[0], pick[1], TRANSIT[2]] + pick[3:])
            move_to(TRANSIT + pick[3:])
        except Exception as error:
            print(f"transit pose refused ({error}); going straight to the frame")

    # The place position carries the yaw of the beam's side of the frame.
    place = get_place_position(step, name)
    move_to(above(place, SAFE_DISTANCE))
    move_to(place)
    open_gripper()
    move_to(above(place, SAFE_DISTANCE))

go_home()
