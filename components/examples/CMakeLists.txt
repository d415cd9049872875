# The example of docs/writing-a-component.md (test/docs_test checks the page quotes this file).
lineup_add_component(echo SOURCES echo.cpp)
