host: {name: x}
components:
  - {name: t, library: fixture_bad_abi}
