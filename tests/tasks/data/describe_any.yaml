# "Tell me what is the largest object on the bookshelf": no category named.
version: 1
name: describe_any
inputs:
  answer: {type: any, default: null}
tasks:
  - {id: t1, kind: describe, args: {what: objects, property: largest, where: bookshelf}}
policy: {on_failure: abort}
tasks_dir: ../../../missions/tasks
