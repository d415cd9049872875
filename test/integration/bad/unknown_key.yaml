host: {name: x}
components:
  - {name: t, library: talker, parameters: {rate_hz: 2, speed: 3}}
