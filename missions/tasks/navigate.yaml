# yaml-language-server: $schema=../homebot.schema.json
# Task machine of the `navigate` task kind: "go to the kitchen", "navigate to the desk",
# "... and bring it to me". The command language fills `to` with a location, a room or
# `operator` (the person at the instruction point); the navigate skill resolves each against
# the world the backend loaded, plans on the map and drives with the lidar localisation.
version: 1
name: navigate
description: Drive to a location's approach pose, into a room, or back to the operator.
inputs:
  to: {type: str, doc: "a location, a room, or 'operator'"}
outcomes: [succeeded, failed]
initial: drive
states:
  drive:
    skill: navigate
    params: {to: $to}
    transitions:
      succeeded: succeeded
      blocked: replan              # the way stayed blocked: plan again from where the robot is
      no_valid_path: failed
      goal_occupied: wait          # someone stands on the approach pose: give them a moment, plan again
      localisation_lost: failed
      timeout: failed
      failed: failed
  wait:
    skill: wait
    params: {seconds: 3}
    transitions: {else: replan}
  replan:
    skill: navigate
    params: {to: $to}
    transitions:
      succeeded: succeeded
      blocked: failed
      no_valid_path: failed
      goal_occupied: failed
      localisation_lost: failed
      timeout: failed
      failed: failed
