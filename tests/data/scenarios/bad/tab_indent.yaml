# expect: 3:1 tab character used for indentation
plant:
	M: 10
