# Included by include_same_key.yaml: like missions/tasks/pick.yaml, an input (`object`) and an
# output with a default (`it`) that the includer maps onto one key of its own.
version: 1
name: take
inputs:
  object: {type: any}
outputs:
  it: {type: any, default: null}
outcomes: [succeeded, failed]
initial: seen
states:
  seen:
    skill: check
    params: {condition: "$object == 'cup'"}
    transitions: {succeeded: hold, failed: failed}
  hold:
    skill: set
    params: {key: it, value: cup in hand}
