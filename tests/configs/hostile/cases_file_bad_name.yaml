# expect: cases_bad_name.csv:2: name = ... Violated constraint: not . or ..
cases_file: cases_bad_name.csv
