--- !tag
- [study, monte_carlo]
- ? {complex: key}
  : value
- |
  literal
  block
...
