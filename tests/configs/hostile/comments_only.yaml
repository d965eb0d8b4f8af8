# expect: the study is empty
# nothing but comments
