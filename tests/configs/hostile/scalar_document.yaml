# expect: the document
just some text
