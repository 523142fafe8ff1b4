# expect: 3:3 tab character used for indentation
plant:
  	M: 10
