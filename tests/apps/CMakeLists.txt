# End-to-end tests of the `ferry` program.
