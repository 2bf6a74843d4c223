# Bad study: nothing but comments.
# name: small

   
# cases: []
