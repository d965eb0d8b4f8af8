# expect: :2: YAML syntax error: text after the end of the document
,#nte_carloarls:
4
