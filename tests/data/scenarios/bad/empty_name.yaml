# expect: 2:7 name must not be empty
name: ""
