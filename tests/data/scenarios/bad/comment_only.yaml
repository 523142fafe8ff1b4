# expect: 1:1 empty scenario file
# just a comment

   # another
