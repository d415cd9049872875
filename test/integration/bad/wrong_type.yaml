host: {name: x}
components:
  - {name: t, library: talker, parameters: {rate_hz: fast}}
