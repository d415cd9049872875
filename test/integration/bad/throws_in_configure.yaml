host: {name: x}
components:
  - {name: good, library: talker}
  - {name: cam, library: fixture_throwing}
