# yaml-language-server: $schema=../homebot.schema.json
# RoboCup@Home Clean the Table (simplified): take the dishes from the kitchen table to the sink,
# one at a time, until none is found. The dishwasher of the rulebook is the sink in the simulated
# home. Scored per item from the world's truth: `homebot eval clean_the_table` (sim/competitions.py).
version: 1
name: clean_the_table
description: Carry the dishes on the kitchen table to the sink, one by one.
blackboard:
  found: {type: any, default: null}
  carried: {type: any, default: null}
outcomes: [succeeded, failed]
initial: clear
states:
  clear:
    repeat:
      name: one_item
      sequence:
        - include: ../tasks/navigate.yaml
          with: {to: kitchen table}
        - include: ../tasks/find_object.yaml
          with: {category: dishes, where: kitchen table}
          remap: {it: found}
        - include: ../tasks/pick.yaml    # its output to its own key
          with: {object: $found}
          remap: {it: carried}
        - include: ../tasks/navigate.yaml
          with: {to: sink}
        - include: ../tasks/place.yaml
          with: {"on": sink}
    times: 4
    transitions: {succeeded: done, failed: done}
  done:
    skill: say
    params: {text: "The table is clear."}
    transitions: {else: succeeded}
