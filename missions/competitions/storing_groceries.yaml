# yaml-language-server: $schema=../homebot.schema.json
# RoboCup@Home Storing Groceries (Stage I): move the objects on the table into the cabinet with
# shelves, one at a time, until the table is clear or five are stored. In the simulated home the
# cabinet is the living room's bookshelf. Scored per object from the world's truth
# (`homebot eval storing_groceries`, sim/competitions.py). Not done: grouping by category on the
# shelves (the robot puts each object on the free spot the place skill finds).
version: 1
name: storing_groceries
description: Move the objects from the table into the cabinet, one by one.
inputs:
  table: {type: str, default: kitchen table}
  cabinet: {type: str, default: bookshelf}
outcomes: [succeeded, failed]
initial: store
states:
  store:
    repeat:
      include: parts/tidy_one.yaml
      with: {where: $table, to: $cabinet}
    times: 5
    transitions: {succeeded: done, else: done}
  done:
    skill: say
    params: {text: "I have stored the groceries."}
    transitions: {else: succeeded}
