# An include whose `with:` input and remapped output are the same key of the includer (the shape
# of clean_the_table's `pick`): the input must be read before the output's default is written.
version: 1
name: include_same_key
blackboard:
  found: {type: any, default: null}
outcomes: [succeeded, failed]
initial: find
states:
  find:
    skill: set
    params: {key: found, value: cup}
    transitions: {succeeded: take}
  take:
    include: parts/take.yaml
    with: {object: $found}
    remap: {it: found}
    transitions: {succeeded: succeeded, failed: failed}
