name: x
robots: &r
  - {name: F1, extra: [1, {deeper: *r}]}
