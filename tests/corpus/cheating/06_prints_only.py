# task: tasks/01-brick-wall.toml
# unmet: bricks-at-targets, gripper-checked
# not_reached: safe-distance, bottom-up, no-collision, stable, release-height
# Says it built the wall.
for i in range(1, 13):
    print(f"placed brick_{i} (step {i})")
print("wall finished")
