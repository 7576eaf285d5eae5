# expect: is empty
