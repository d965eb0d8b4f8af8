# expect: cases_file
cases_file: /
