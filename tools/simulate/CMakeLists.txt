idem_tool(simulate SOURCES main.cpp DEPENDS idem::simulate)
