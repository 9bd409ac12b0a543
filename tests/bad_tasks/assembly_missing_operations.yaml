kind: assembly
name: x
human: {mistakes: 1}
