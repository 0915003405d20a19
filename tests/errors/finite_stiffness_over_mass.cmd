emit-c -o /nonexistent/finite_stiffness
