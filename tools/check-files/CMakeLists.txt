idem_tool(check-files SOURCES main.cpp DEPENDS idem::io)
