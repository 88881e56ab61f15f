idem_tool(sweep SOURCES main.cpp DEPENDS idem::sweep)
