# expect: cases_invalid_utf8.csv:2: name = G\xc3(C. Violated constraint: valid UTF-8
cases_file: cases_invalid_utf8.csv
