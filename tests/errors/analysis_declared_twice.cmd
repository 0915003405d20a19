run --analysis sw
