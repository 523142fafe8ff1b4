# expect: 2:8 control character 0x01
name: ab
