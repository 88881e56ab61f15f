idem_tool(assemble-column SOURCES main.cpp DEPENDS idem::assembly)
