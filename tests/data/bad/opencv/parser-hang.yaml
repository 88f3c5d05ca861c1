%YAML:1.0
---x:
    - 700
 2  - 0
vehicle:
  wheels: 
