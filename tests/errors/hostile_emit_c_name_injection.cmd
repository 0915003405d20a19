emit-c -o /nonexistent/x;int/**/pwned=1;
