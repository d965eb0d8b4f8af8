# expect: the study is empty
~
