# The "vision" computer's half of a two-computer split.
host: {name: vision}
components:
  - name: listener
    library: listener
