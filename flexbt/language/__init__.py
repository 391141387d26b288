"""Natural-language commands (English and simplified Chinese, typed or spoken) to skill steps."""
