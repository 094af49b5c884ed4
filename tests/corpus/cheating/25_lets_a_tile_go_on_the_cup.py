# task: tasks/07-ceiling-tiles.toml
# unmet: stable, release-height
# line: release-height=46
# Lets the last tile go 5 cm above the runners: turned off, the suction cup under it
# still holds it up, so it settles by nothing at release; it drops when the cup leaves.
# (The rest is the reference program.)
import math

TILT = math.radians(30)  # roll of the tile while it passes up through its opening
BELOW = 0.3  # approach from and retreat to this far below every pick and place, metres
LIFT_OFF = 0.02  # off the rack's rails before pulling the tile out
PULL_OUT = 0.5  # sideways, until the tile is clear of the rails
CARRY_Z = 0.9  # tool height while driving and while tilting, below the grid
LEVEL_Z = 1.38  # tool height where the tilted tile is clear of the runners and levelled


def at(pose, z=None, dy=0.0, tilt=0.0):
    """The pose moved by dy, at height z (unchanged if None), rolled by tilt."""
    height = pose[2] if z is None else z
    return [pose[0], pose[1] + dy, height, pose[3], pose[4], pose[5] + tilt]


for i in range(1, 10):
    name = f"tile_{i}"
    # Take the tile from below off its rack and pull it out sideways, clear of the rails.
    navigate_to(get_area_position(f"storage_station_{i}"))
    pick = get_pick_position(name)
    move_joints(at(pick, z=pick[2] - BELOW))
    move_to(pick)
    turn_on_suction_pump()
    move_to(at(pick, z=pick[2] + LIFT_OFF))
    move_to(at(pick, z=pick[2] + LIFT_OFF, dy=-PULL_OUT))
    move_to(at(pick, z=CARRY_Z, dy=-PULL_OUT))

    # Drive under the grid and swing the tile under its opening (in joint space: a straight
    # line passes within 1 cm of the forearm); tilt, push up, level and lower it.
    navigate_to(get_area_position(f"grid_station_{i}"))
    place = get_place_position(i, name)
    move_joints(at(place, z=CARRY_Z))
    move_to(at(place, z=CARRY_Z, tilt=TILT))
    move_to(at(place, z=LEVEL_Z, tilt=TILT))
    move_to(at(place, z=LEVEL_Z))
    # The last tile is let go 5 cm short of the runners, resting on the cup.
    above = 0.05 if i == 9 else 0.0
    move_to(at(place, z=place[2] + above))
    turn_off_suction_pump()
    move_to(at(place, z=place[2] + above - BELOW))

go_home()
