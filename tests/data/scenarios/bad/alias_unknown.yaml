# expect: 2:14 anchor is not defined
description: *nothing
