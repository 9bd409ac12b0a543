kind: assembly
name: x
operations:
  - {id: housing, robot: 2}
  - {id: cover, after: [husing], human: 3}
