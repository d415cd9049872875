host: {name: x}
components:
  - {name: t, library: no_such_component}
