name: syntax
wheels:
  - name: a
    kind: [fixed
