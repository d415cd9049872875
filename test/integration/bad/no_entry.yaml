host: {name: x}
components:
  - {name: t, library: fixture_no_entry}
