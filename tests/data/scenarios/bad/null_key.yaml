# expect: 3:1 a key must be a plain name
? 
: 5
