host: {name: x}
components:
  - {name: t, library: talker}
  - {name: t, library: listener}
